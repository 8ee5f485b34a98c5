version: 1
robots:
  arm:
    urdf: models/arm.urdf
    srdf: models/arm.srdf
    grippers:
      hand: {link: tool0, pose: {xyz: [0, 0, 0.05]}, clearance: 0.03, joints: [finger_joint]}
