version: 1
robots:
  arm: {urdf: models/arm.urdf, srdf: models/arm.srdf}
problem:
  initial:
    group_states: {arm: hmoe}
