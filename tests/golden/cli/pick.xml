<statemachine name="pick" initial="approach">
  <environment>
    <surface><position>0.2 0.55</position><size>1.0 0.8</size><height>0</height></surface>
    <object name="box">
      <shape>box</shape><size>0.05 0.05 0.10</size><mass>0.15</mass>
      <position>0.2 0.6 0.05</position><approach>0 0 -1</approach>
    </object>
  </environment>
  <state name="approach" type="move"><movement>free</movement><distance>0.15</distance></state>
  <state name="grasp_box" type="grasp"><hand_shape>cylindrical</hand_shape></state>
  <state name="lift" type="transport">
    <movement>guarded</movement><path><position>0.2 0.6 0.25</position></path>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>
  <transition origin="approach" destination="grasp_box"><success/></transition>
  <transition origin="approach" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="grasp_box" destination="lift"><success/><grasp_stable/></transition>
  <transition origin="grasp_box" destination="fail_end"><failure/></transition>
  <transition origin="grasp_box" destination="fail_end"><timeout duration="20"/></transition>
  <transition origin="lift" destination="success_end"><success/><grasp_stable/></transition>
  <transition origin="lift" destination="fail_end"><grasp_lost/></transition>
  <transition origin="lift" destination="fail_end"><timeout duration="20"/></transition>
</statemachine>
