# Row pitch: the seed's bulkhead head strike (assets/runs/bulkhead-head-strike.yaml) with the
# bulkhead from 33 in (the nearest that clears the seated occupant) to 41 in ahead of the seat.
# Run: crashreel study assets/studies/row-pitch.yaml -o row-pitch
base: ../runs/bulkhead-head-strike.yaml
title: bulkhead row pitch
vary:
  ahead.row_pitch_in: { from: 33, to: 41, step: 1 }
results: [far.hic, hic36.hic, head_strike.t, head_strike.speed_ft_s,
          head_strike.max_deflection_in, peaks.head_g, max_head_excursion_in, far.pass]
plots:
  - { x: ahead.row_pitch_in, y: far.hic, right: head_strike.speed_ft_s,
      title: "FAR HIC and head impact speed against row pitch" }
stills: { at: [head-strike, max-excursion], size: [480, 270] }
contact_sheet: max-excursion
movies: false
