# A preset with every construct the parser meets: nesting, dotted keys, an anchor and alias.
laser:
  threshold: 40
  segments: 23
  method: refined
vo.resample_factor: 4
slam:
  filter: fastslam
log.level: debug
display: &d
  grid_spacing_m: 0.25
