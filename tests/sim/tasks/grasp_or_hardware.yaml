# A grasp whose only way out besides success is a hardware failure: when the grasp fails the
# run ends at once (a hardware_failure alone does not keep it alive until the maximum time).
statemachine:
  name: grasp_or_hardware
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15, position: [0.2, 0.6, 0.05],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: guarded, hand_shape: parallel_preshape, object: box}
    - {name: grasp, type: grasp, hand_shape: parallel, object: box}
    - {name: done, type: success}
    - {name: broken, type: failure}
  transitions:
    - {origin: approach, destination: grasp, events: [success]}
    - {origin: approach, destination: broken, events: [hardware_failure]}
    - {origin: grasp, destination: done, events: [success, grasp_stable]}
    - {origin: grasp, destination: broken, events: [hardware_failure]}
