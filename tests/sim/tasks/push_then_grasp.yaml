statemachine:
  name: push_then_grasp
  environment:
    surface:
      position:
      - 0.2
      - 0.55
      size:
      - 1.0
      - 0.8
      height: 0.0
    objects:
    - name: box
      shape: box
      size:
      - 0.05
      - 0.05
      - 0.05
      mass: 0.1
      position:
      - 0.15
      - 0.6
      - 0.025
      approach:
      - 0
      - 0
      - -1
    obstacles:
    - name: wall
      shape: box
      size:
      - 0.02
      - 0.3
      - 0.04
      position:
      - 0.33
      - 0.6
      - 0.02
  states:
  - name: approach
    type: move
    movement: free
    hand_shape: closed
    path:
    - position:
      - 0.08
      - 0.6
      - 0.12
  - name: lower
    type: move
    movement: guarded
    path:
    - position:
      - 0.08
      - 0.6
      - 0.03
    velocity: 0.1
  - name: push
    type: push
    movement: guarded
    object: box
    velocity: 0.05
    path:
    - position:
      - 0.4
      - 0.6
      - 0.03
    force_threshold: 8
  - name: back_off
    type: move
    movement: guarded
    path:
    - position:
      - 0.2
      - 0.6
      - 0.2
  - name: over_box
    type: move
    movement: free
    hand_shape: open
    path:
    - position:
      - 0.295
      - 0.6
      - 0.2
  - name: preshape
    type: move
    movement: guarded
    hand_shape: cylindrical_preshape
    path:
    - position:
      - 0.295
      - 0.6
      - 0.025
    velocity: 0.1
  - name: grasp
    type: grasp
    hand_shape: cylindrical
    object: box
  - name: lift
    type: transport
    movement: guarded
    path:
    - position:
      - 0.295
      - 0.6
      - 0.2
    velocity: 0.15
  - name: success_end
    type: success
  - name: fail_end
    type: failure
  transitions:
  - origin: approach
    destination: lower
    events:
    - success
  - origin: approach
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: lower
    destination: push
    events:
    - success
  - origin: lower
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: push
    destination: back_off
    events:
    - success
  - origin: push
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: back_off
    destination: over_box
    events:
    - success
  - origin: back_off
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: over_box
    destination: preshape
    events:
    - success
  - origin: over_box
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: preshape
    destination: grasp
    events:
    - success
  - origin: preshape
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: grasp
    destination: lift
    events:
    - success
    - grasp_stable
  - origin: grasp
    destination: fail_end
    events:
    - grasp_lost
  - origin: grasp
    destination: fail_end
    events:
    - timeout:
        duration: 20
  - origin: lift
    destination: success_end
    events:
    - success
    - grasp_stable
  - origin: lift
    destination: fail_end
    events:
    - grasp_lost
  - origin: lift
    destination: fail_end
    events:
    - timeout:
        duration: 20
