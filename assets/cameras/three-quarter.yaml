# A fixed three-quarter view from front-left above, in perspective, framed on the first
# instant (the same framing for every run of the same seat).
preset: iso
projection: perspective
fov_deg: 30
fit: initial
zoom: 1.2
