# A cylinder (r 2.5 cm, 10 cm long) lying on its side on the table (roll 90: its axis along y),
# grasped from above and lifted: the goal, lifted at least 10 cm, not turned in the hand.
statemachine:
  name: lying_cylinder
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: can, shape: cylinder, size: [0.025, 0.10], mass: 0.1, position: [0.2, 0.6, 0.025],
         orientation: [90, 0, 0], approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: can, distance: 0.12}
    - {name: preshape, type: move, movement: guarded, hand_shape: parallel_preshape, object: can, velocity: 0.1}
    - {name: grasp, type: grasp, object: can}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.17]}], velocity: 0.15}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: lift, destination: success_end, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 20}}]}
