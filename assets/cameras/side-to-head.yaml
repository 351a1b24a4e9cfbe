# The side view, closing in on the head as it travels forward: for head-strike studies.
keys:
  - { t: 0%, preset: side }
  - { t: 40%, preset: side, zoom: 1.2 }
  - { t: 70%, preset: side, zoom: 2.2, pan: [-0.1, 0.14] }
  - { t: 100%, preset: side, zoom: 2.2, pan: [-0.1, 0.14] }
