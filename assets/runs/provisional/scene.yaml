# The bundled example run of `crashreel demo`: a scripted (provisional) jack-knife on an ideal
# FAR 25.562 Test 2 pulse from the seated posture, until the simulation core writes real runs.
poses: poses.csv
sled: sled.csv
occupant: ../../occupants/50th-male/occupant.yaml
units: in
objects:
  - { name: seat, geometry: ../../seats/seat.obj, attach: sled, color: "#6f7684", units: in }
  - { name: floor, geometry: ../../seats/floor.obj, attach: sled, color: "#c3c7cf", units: in }
view: { mode: shaded, ref: sled, background: "#ffffff" }
camera: { preset: side, projection: ortho }
output: { size: [1280, 720], fps: 30, slowdown: 20 }
overlay: { time: true }
