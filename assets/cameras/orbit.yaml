# Orbit: from the side (occupant's left) round the front to the right side over the run,
# rising a little on the way. crashreel render SCENE.yaml --camera-script orbit -o orbit.mp4
keys:
  - { t: 0%, preset: side, elevation_deg: 5 }
  - { t: 50%, preset: iso }
  - { t: 100%, preset: front, azimuth_deg: 60, elevation_deg: 10 }
