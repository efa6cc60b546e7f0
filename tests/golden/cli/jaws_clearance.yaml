# open jaws beside walls: 'boxed' stands in a slot every roll of the open hand meets 1 cm above
# it, where over_boxed stops (MPC505; 10 cm above, it clears the 4 cm walls);
# the Panda's default roll would put a jaw on 'rail' beside 'cube', so the hand turns (MPC506)
statemachine:
  name: jaws_clearance
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: cube, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, position: [0.1, 0.6, 0.025]}
      - {name: boxed, shape: box, size: [0.05, 0.05, 0.05], mass: 0.1, position: [0.3, 0.6, 0.025]}
    obstacles:
      - {name: rail, shape: box, size: [0.2, 0.02, 0.04], position: [0.1, 0.645, 0.02]}
      - {name: slot_n, shape: box, size: [0.12, 0.02, 0.04], position: [0.3, 0.645, 0.02]}
      - {name: slot_s, shape: box, size: [0.12, 0.02, 0.04], position: [0.3, 0.555, 0.02]}
      - {name: slot_e, shape: box, size: [0.02, 0.07, 0.04], position: [0.345, 0.6, 0.02]}
      - {name: slot_w, shape: box, size: [0.02, 0.07, 0.04], position: [0.255, 0.6, 0.02]}
  states:
    - {name: over_cube, type: move, movement: free, hand_shape: open, object: cube, distance: 0.1}
    - {name: grasp_cube, type: grasp, object: cube}
    - {name: over_boxed, type: move, movement: free, hand_shape: open, object: boxed, distance: 0.01}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: over_cube, destination: grasp_cube, events: [success]}
    - {origin: over_cube, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: grasp_cube, destination: over_boxed, events: [success, grasp_stable]}
    - {origin: grasp_cube, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: over_boxed, destination: success_end, events: [success]}
    - {origin: over_boxed, destination: fail_end, events: [{timeout: {duration: 15}}]}
