# The 50th-percentile occupant seated in the passenger seat (static posture), for stills of
# the default assets: crashreel still assets/scenes/seated.yaml --time 0 -o seated.png
poses: ../postures/seated.csv
occupant: ../occupants/50th-male/occupant.yaml
units: in
objects:
  - { name: seat, geometry: ../seats/seat.obj, attach: sled, color: "#6f7684", units: in }
  - { name: armrests, geometry: ../seats/seat-armrests.obj, attach: sled, color: "#5b616d", units: in }
  - { name: floor, geometry: ../seats/floor.obj, attach: sled, color: "#c3c7cf", units: in }
view: { mode: shaded, background: "#ffffff" }
camera: { preset: side }
output: { size: [960, 540] }
