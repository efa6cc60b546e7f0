# The paper's Fig. 2 (grasp and lift) in YAML: element for element the same ASM as grasp_and_lift.xml.
statemachine:
  states:
    - name: approach
      type: move
      movement: free
      hand_shape: open
    - name: preshape_hand
      type: move
      movement: guarded
      hand_shape: pinch_grasp_preshape
    - name: grasp_object
      type: grasp
      movement: guarded
      hand_shape: pinch_grasp
    - name: lift_object
      type: transport
      movement: guarded
      hand_shape: pinch_grasp
      path:
        - position: [0.2, 0.6, 0.25]
    - name: success_end
      type: success
    - name: fail_end
      type: failure
  transitions:
    - origin: approach
      destination: preshape_hand
      events: [success]
    - origin: preshape_hand
      destination: grasp_object
      events: [success]
    - origin: grasp_object
      destination: lift_object
      events: [success, grasp_stable]
    - origin: lift_object
      destination: fail_end
      events: [grasp_lost]
    - origin: lift_object
      destination: success_end
      events: [success, grasp_stable]
