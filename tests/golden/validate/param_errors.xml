<statemachine>
  <environment>
    <object name="cup">
      <shape>cylinder</shape><size>0.04 0.1</size><mass>0.2</mass>
      <position>0.2 0.6 0.05</position>
    </object>
  </environment>
  <state name="approach" type="move">
    <movement>fast</movement>
    <velocity>5</velocity>
    <object>mug</object>
  </state>
  <state name="grasp_cup" type="grasp">
    <hand_shape>pinch_grasps</hand_shape>
    <path><position>0.2 0.6 0.1</position></path>
  </state>
  <state name="carry" type="transport">
    <movement>constrained</movement>
    <acceleration>-1</acceleration>
  </state>
  <state name="slide_it" type="slide">
    <path><position>0.2 abc 0.1</position></path>
    <force_range>8 2</force_range>
  </state>
  <state name="done" type="success"/>
  <state name="failed" type="failure"/>
  <transition origin="approach" destination="grasp_cup"><success/></transition>
  <transition origin="approach" destination="failed"><timeout/></transition>
  <transition origin="grasp_cup" destination="carry"><success/><grasp_stable/></transition>
  <transition origin="grasp_cup" destination="failed"><grasp_lost duration="3"/></transition>
  <transition origin="carry" destination="slide_it"><success/></transition>
  <transition origin="carry" destination="failed"><hardware_failure/></transition>
  <transition origin="slide_it" destination="done"><success/></transition>
  <transition origin="slide_it" destination="failed"><timeout duration="9999"/></transition>
</statemachine>
