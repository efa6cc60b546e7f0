# a 7 cm cube from above: the Panda's jaws open to 77.7 mm where they hold it, 3.9 mm a side
statemachine:
  name: tight_opening
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: cube, shape: box, size: [0.07, 0.07, 0.07], mass: 0.2,
         position: [0.2, 0.6, 0.035], approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: cube}
    - {name: grasp_object, type: grasp, object: cube}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp_object, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_object, destination: success_end, events: [success, grasp_stable]}
    - {origin: grasp_object, destination: fail_end, events: [{timeout: {duration: 20}}]}
