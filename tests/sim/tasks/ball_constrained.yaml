# A 3 cm (radius) ball picked from above, carried with its orientation fixed (a constrained
# transport) and put down on the table: the goal, within 4 cm of (0.05, 0.5), resting there.
statemachine:
  name: ball_constrained
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: ball, shape: sphere, size: [0.03], mass: 0.1, position: [0.2, 0.6, 0.03],
         approach: [0, 0, -1]}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: ball, distance: 0.15}
    - {name: preshape, type: move, movement: guarded, hand_shape: spherical_preshape, object: ball, velocity: 0.1}
    - {name: grasp, type: grasp, hand_shape: spherical, object: ball}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.2, 0.6, 0.30]}], velocity: 0.15}
    - {name: carry, type: transport, movement: constrained, fixed_axes: [x, y], path: [{position: [0.05, 0.5, 0.30]}], velocity: 0.2}
    - {name: put_down, type: place, movement: guarded, velocity: 0.05, force_threshold: 4}
    - {name: let_go, type: release, hand_shape: open, distance: 0.08}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [failure]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: lift, destination: carry, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: carry, destination: put_down, events: [success, grasp_stable]}
    - {origin: carry, destination: fail_end, events: [grasp_lost]}
    - {origin: carry, destination: fail_end, events: [{timeout: {duration: 15}}]}
    - {origin: put_down, destination: let_go, events: [success]}
    - {origin: put_down, destination: fail_end, events: [failure]}
    - {origin: put_down, destination: fail_end, events: [{timeout: {duration: 10}}]}
    - {origin: let_go, destination: success_end, events: [success]}
    - {origin: let_go, destination: fail_end, events: [{timeout: {duration: 10}}]}
