# A box carried over a 12 cm fence (a movable 0.5 kg board) and put down 14 cm behind it; the
# goal: the box at its target, upright, the fence not moved (the trace records obstacles).
statemachine:
  name: over_obstacle
  environment:
    surface: {position: [0.2, 0.55], size: [1.0, 0.8], height: 0.0}
    objects:
      - {name: box, shape: box, size: [0.05, 0.05, 0.10], mass: 0.15, position: [0.32, 0.6, 0.05],
         approach: [0, 0, -1]}
    obstacles:
      - {name: fence, shape: box, size: [0.02, 0.2, 0.12], position: [0.18, 0.6, 0.06], mass: 0.5}
  states:
    - {name: approach, type: move, movement: free, hand_shape: open, object: box, distance: 0.15}
    - {name: preshape, type: move, movement: guarded, hand_shape: cylindrical_preshape, object: box, velocity: 0.1}
    - {name: grasp, type: grasp, hand_shape: cylindrical, object: box, grip_force: 15}
    - {name: lift, type: transport, movement: guarded, path: [{position: [0.32, 0.6, 0.3]}], velocity: 0.15}
    - {name: carry, type: transport, movement: guarded, path: [{position: [0.04, 0.6, 0.3]}], velocity: 0.2}
    - {name: put_down, type: place, movement: guarded, velocity: 0.05, force_threshold: 4}
    - {name: let_go, type: release, hand_shape: open, distance: 0.08}
    - {name: retreat, type: move, movement: guarded, path: [{position: [0.04, 0.6, 0.3]}]}
    - {name: success_end, type: success}
    - {name: fail_end, type: failure}
  transitions:
    - {origin: approach, destination: preshape, events: [success]}
    - {origin: approach, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: preshape, destination: grasp, events: [success]}
    - {origin: preshape, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: grasp, destination: lift, events: [success, grasp_stable]}
    - {origin: grasp, destination: fail_end, events: [grasp_lost]}
    - {origin: grasp, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: lift, destination: carry, events: [success, grasp_stable]}
    - {origin: lift, destination: fail_end, events: [grasp_lost]}
    - {origin: lift, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: carry, destination: put_down, events: [success, grasp_stable]}
    - {origin: carry, destination: fail_end, events: [grasp_lost]}
    - {origin: carry, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: put_down, destination: let_go, events: [success]}
    - {origin: put_down, destination: fail_end, events: [failure]}
    - {origin: put_down, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: let_go, destination: retreat, events: [success]}
    - {origin: let_go, destination: fail_end, events: [{timeout: {duration: 20}}]}
    - {origin: retreat, destination: success_end, events: [success]}
    - {origin: retreat, destination: fail_end, events: [{timeout: {duration: 20}}]}
