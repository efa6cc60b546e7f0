# A newcomer's grasp straight from a stand-off 10 cm above the box, with no guarded preshape
# move in between: the parallel grasp approaches along the tool axis before it closes.
statemachine:
  name: grasp_from_standoff
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15, position: [0.25, 0.6, 0.05],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: parallel_preshape, object: box, distance: 0.10}
    - {name: grasp, type: grasp, object: box}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.25, 0.6, 0.25]}], velocity: 0.15}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: grasp, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [grasp_lost]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: lift, destination: success_end, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 20}}]}
