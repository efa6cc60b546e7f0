<!-- A 3 cm radius, 15 cm bottle grasped from the side, the hand coming along +x (from -x), and
     lifted 15 cm: the goal, lifted at least 10 cm and standing (tilt < 15 degrees). -->
<statemachine name="side_bottle_from_mx" initial="approach">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="bottle">
      <shape>cylinder</shape>
      <size>0.03 0.15</size>
      <mass>0.15</mass>
      <position>0.25 0.6 0.075</position>
      <approach>1 0 0</approach>
    </object>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
    <object>bottle</object>
  </state>
  <state name="preshape" type="move">
    <movement>guarded</movement>
    <hand_shape>parallel_preshape</hand_shape>
    <object>bottle</object>
  </state>
  <state name="grasp" type="grasp">
    <object>bottle</object>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.25 0.6 0.22499999999999998</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="success_end" type="success">
  </state>
  <state name="fail_end" type="failure">
  </state>
  <transition origin="approach" destination="preshape">
    <success/>
  </transition>
  <transition origin="approach" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="preshape" destination="grasp">
    <success/>
  </transition>
  <transition origin="preshape" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="grasp" destination="lift">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="grasp" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="grasp" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="lift" destination="success_end">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="lift" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="lift" destination="fail_end">
    <timeout duration="20"/>
  </transition>
</statemachine>
