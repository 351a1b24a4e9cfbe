# The seed's bulkhead coefficient sweep (1993 FAA report, chapter 4): the head strike on a
# bulkhead 35 in ahead (assets/runs/bulkhead-head-strike.yaml: 16.9 g triangle over 160 ms at
# 44 ft/s, lap belt, Hybrid II), padding F = A (e^{B d} - 1) + C d' with C = C0 e^{B d}, varying
# the padding's stiffness scale A (lb), around the seed's 720 lb, the other two at the seed's values.
# Run: crashreel study assets/studies/bulkhead-A.yaml -o bulkhead-A
base: ../runs/bulkhead-head-strike.yaml
title: bulkhead padding, A_lb
vary:
  ahead.contact.A_lb: [360, 540, 720, 900, 1080]
results: [far.hic, hic36.hic, head_strike.t, head_strike.speed_ft_s,
          head_strike.max_deflection_in, peaks.head_g, max_head_excursion_in, far.pass]
plots:
  - { x: ahead.contact.A_lb, y: far.hic, right: head_strike.max_deflection_in,
      title: "FAR HIC and padding deflection against A_lb" }
stills: { at: [head-strike, max-excursion], size: [480, 270] }
contact_sheet: max-excursion
movies: false
