# The seed's bulkhead coefficient sweep (1993 FAA report, chapter 4): the head strike on a
# bulkhead 35 in ahead (assets/runs/bulkhead-head-strike.yaml: 16.9 g triangle over 160 ms at
# 44 ft/s, lap belt, Hybrid II), padding F = A (e^{B d} - 1) + C d' with C = C0 e^{B d}, varying
# the padding's exponent B (/in), around the seed's 0.71 /in, the other two at the seed's values.
# Run: crashreel study assets/studies/bulkhead-B.yaml -o bulkhead-B
base: ../runs/bulkhead-head-strike.yaml
title: bulkhead padding, B_per_in
vary:
  ahead.contact.B_per_in: [0.5, 0.6, 0.71, 0.8, 0.9]
results: [far.hic, hic36.hic, head_strike.t, head_strike.speed_ft_s,
          head_strike.max_deflection_in, peaks.head_g, max_head_excursion_in, far.pass]
plots:
  - { x: ahead.contact.B_per_in, y: far.hic, right: head_strike.max_deflection_in,
      title: "FAR HIC and padding deflection against B_per_in" }
stills: { at: [head-strike, max-excursion], size: [480, 270] }
contact_sheet: max-excursion
movies: false
