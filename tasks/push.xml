<!-- The push action of the paper's Fig. 18(a): clear the way by pushing the blocker aside
     (to +x, away from where pick_and_place_fig18.xml puts the target down).
     The environment is the scene of Sec. 5.3, shared with pick_and_place_fig18.xml. -->
<statemachine name="push">
  <environment>
    <surface><position>0.2 0.55</position><size>1.0 0.8</size><height>0.0</height></surface>
    <object name="blocker">
      <shape>box</shape><size>0.05 0.05 0.05</size><mass>0.1</mass>
      <position>0.25 0.5 0.025</position><approach>1 0 0</approach>
    </object>
    <object name="target">
      <shape>box</shape><size>0.05 0.05 0.10</size><mass>0.15</mass>
      <position>0.2 0.65 0.05</position><approach>0 0 -1</approach>
    </object>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>closed</hand_shape>
    <path><position>0.15 0.5 0.12</position></path>
  </state>
  <state name="lower" type="move">
    <movement>guarded</movement>
    <path><position>0.15 0.5 0.035</position></path>
    <velocity>0.1</velocity>
  </state>
  <state name="push_object" type="push">
    <movement>guarded</movement>
    <object>blocker</object>
    <path><position>0.38 0.5 0.035</position></path>
    <velocity>0.08</velocity>
  </state>
  <state name="retreat" type="move">
    <movement>guarded</movement>
    <path><position>0.38 0.5 0.15</position></path>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>
  <transition origin="approach" destination="lower"><success/></transition>
  <transition origin="approach" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="lower" destination="push_object"><success/></transition>
  <transition origin="lower" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="push_object" destination="retreat"><success/></transition>
  <transition origin="push_object" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="push_object" destination="fail_end"><hardware_failure/></transition>
  <transition origin="retreat" destination="success_end"><success/></transition>
  <transition origin="retreat" destination="fail_end"><timeout duration="10"/></transition>
</statemachine>
