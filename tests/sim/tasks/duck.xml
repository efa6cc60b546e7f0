<!-- pybullet_data's duck (scale 0.6), standing on the table with its geometry centred on
     (0.2, 0.6): its URDF's origin lies 2.6 cm along -y of that and 2 cm above its bottom, so the
     position is (0.2, 0.574, 0.0205). Grasped from above and lifted: the goal, lifted at least
     10 cm, not tipped (tilt < 15 degrees). -->
<statemachine name="duck" initial="approach">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="duck">
      <shape>mesh</shape>
      <mesh>duck_vhacd.urdf</mesh>
      <scale>0.6</scale>
      <mass>0.1</mass>
      <position>0.2 0.574 0.0205</position>
      <approach>0 0 -1</approach>
    </object>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
    <object>duck</object>
    <distance>0.12</distance>
  </state>
  <state name="preshape" type="move">
    <movement>guarded</movement>
    <hand_shape>cylindrical_preshape</hand_shape>
    <object>duck</object>
    <velocity>0.1</velocity>
  </state>
  <state name="grasp" type="grasp">
    <object>duck</object>
    <hand_shape>cylindrical</hand_shape>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.2 0.6 0.18</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>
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
    <failure/>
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
