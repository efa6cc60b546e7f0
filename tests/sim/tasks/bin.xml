<!-- A box put into a bin of four static walls (inner 16 x 16 cm, 8 cm high); the goal: inside the
     bin, upright, every wall where it was. -->
<statemachine name="bin" initial="approach">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="box">
      <shape>box</shape>
      <size>0.05 0.05 0.1</size>
      <mass>0.15</mass>
      <position>0.3 0.6 0.05</position>
      <approach>0 0 -1</approach>
    </object>
    <obstacle name="wall_n">
      <shape>box</shape>
      <size>0.18 0.01 0.08</size>
      <position>0.05 0.685 0.04</position>
    </obstacle>
    <obstacle name="wall_s">
      <shape>box</shape>
      <size>0.18 0.01 0.08</size>
      <position>0.05 0.515 0.04</position>
    </obstacle>
    <obstacle name="wall_e">
      <shape>box</shape>
      <size>0.01 0.16 0.08</size>
      <position>0.135 0.6 0.04</position>
    </obstacle>
    <obstacle name="wall_w">
      <shape>box</shape>
      <size>0.01 0.16 0.08</size>
      <position>-0.035 0.6 0.04</position>
    </obstacle>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
    <object>box</object>
    <distance>0.15</distance>
  </state>
  <state name="preshape" type="move">
    <movement>guarded</movement>
    <hand_shape>cylindrical_preshape</hand_shape>
    <object>box</object>
    <velocity>0.1</velocity>
  </state>
  <state name="grasp" type="grasp">
    <hand_shape>cylindrical</hand_shape>
    <object>box</object>
    <grip_force>15</grip_force>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.3 0.6 0.25</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="carry" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.05 0.6 0.25</position>
    </path>
    <velocity>0.2</velocity>
  </state>
  <state name="put_down" type="place">
    <movement>guarded</movement>
    <velocity>0.05</velocity>
    <force_threshold>4</force_threshold>
  </state>
  <state name="let_go" type="release">
    <hand_shape>open</hand_shape>
    <distance>0.08</distance>
  </state>
  <state name="retreat" type="move">
    <movement>guarded</movement>
    <path>
      <position>0.05 0.6 0.3</position>
    </path>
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
  <transition origin="lift" destination="carry">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="lift" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="lift" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="carry" destination="put_down">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="carry" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="carry" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="put_down" destination="let_go">
    <success/>
  </transition>
  <transition origin="put_down" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="let_go" destination="retreat">
    <success/>
  </transition>
  <transition origin="let_go" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="retreat" destination="success_end">
    <success/>
  </transition>
  <transition origin="retreat" destination="fail_end">
    <timeout duration="20"/>
  </transition>
</statemachine>
