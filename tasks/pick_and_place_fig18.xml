<!-- The pick-and-place action of the paper's Fig. 18(b), run after push.xml has cleared the way:
     approach, grasp, lift, transport, place, release. Same scene as push.xml. -->
<statemachine name="pick_and_place_fig18">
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
    <hand_shape>open</hand_shape>
    <object>target</object>
    <distance>0.15</distance>
  </state>
  <state name="preshape_hand" type="move">
    <movement>guarded</movement>
    <hand_shape>parallel_preshape</hand_shape>
    <object>target</object>
  </state>
  <state name="grasp" type="grasp">
    <hand_shape>parallel</hand_shape>
    <object>target</object>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path><position>0.2 0.65 0.22</position></path>
  </state>
  <state name="transport" type="transport">
    <movement>guarded</movement>
    <path><position>0.0 0.55 0.22</position></path>
  </state>
  <state name="place" type="place">
    <movement>guarded</movement>
    <force_threshold>4</force_threshold>
  </state>
  <state name="release" type="release">
    <distance>0.08</distance>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>
  <transition origin="approach" destination="preshape_hand"><success/></transition>
  <transition origin="approach" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="preshape_hand" destination="grasp"><success/></transition>
  <transition origin="preshape_hand" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="grasp" destination="lift"><success/><grasp_stable/></transition>
  <transition origin="grasp" destination="fail_end"><grasp_lost/></transition>
  <transition origin="grasp" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="lift" destination="transport"><success/><grasp_stable/></transition>
  <transition origin="lift" destination="fail_end"><grasp_lost/></transition>
  <transition origin="lift" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="transport" destination="place"><success/><grasp_stable/></transition>
  <transition origin="transport" destination="fail_end"><grasp_lost/></transition>
  <transition origin="transport" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="place" destination="release"><success/></transition>
  <transition origin="place" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="release" destination="success_end"><success/></transition>
  <transition origin="release" destination="fail_end"><timeout duration="10"/></transition>
</statemachine>
