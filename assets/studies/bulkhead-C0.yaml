# The seed's bulkhead coefficient sweep (1993 FAA report, chapter 4): the head strike on a
# bulkhead 35 in ahead (assets/runs/bulkhead-head-strike.yaml: 16.9 g triangle over 160 ms at
# 44 ft/s, lap belt, Hybrid II), padding F = A (e^{B d} - 1) + C d' with C = C0 e^{B d}, varying
# the padding's damping C0 (lb s/in), around the seed's 1.0 lb s/in, the other two at the seed's values.
# Run: crashreel study assets/studies/bulkhead-C0.yaml -o bulkhead-C0
base: ../runs/bulkhead-head-strike.yaml
title: bulkhead padding, C0_lb_s_in
vary:
  ahead.contact.C0_lb_s_in: [0.5, 0.75, 1.0, 1.25, 1.5]
results: [far.hic, hic36.hic, head_strike.t, head_strike.speed_ft_s,
          head_strike.max_deflection_in, peaks.head_g, max_head_excursion_in, far.pass]
plots:
  - { x: ahead.contact.C0_lb_s_in, y: far.hic, right: head_strike.max_deflection_in,
      title: "FAR HIC and padding deflection against C0_lb_s_in" }
stills: { at: [head-strike, max-excursion], size: [480, 270] }
contact_sheet: max-excursion
movies: false
