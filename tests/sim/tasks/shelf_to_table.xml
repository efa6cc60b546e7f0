<!-- A box picked from the top of a 10 cm shelf and put down on the table beside it: the goal, the
     box within 3 cm of (0.08, 0.55), resting on the table (its centre 3 cm up), upright, the
     shelf not moved. -->
<statemachine name="shelf_to_table" initial="approach">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="box">
      <shape>box</shape>
      <size>0.04 0.04 0.06</size>
      <mass>0.1</mass>
      <position>0.3 0.62 0.13</position>
      <approach>0 0 -1</approach>
    </object>
    <obstacle name="shelf">
      <shape>box</shape>
      <size>0.16 0.12 0.1</size>
      <position>0.3 0.62 0.05</position>
      <approach>0 0 -1</approach>
    </obstacle>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
    <object>box</object>
    <distance>0.12</distance>
  </state>
  <state name="preshape" type="move">
    <movement>guarded</movement>
    <hand_shape>parallel_preshape</hand_shape>
    <object>box</object>
    <velocity>0.1</velocity>
  </state>
  <state name="grasp" type="grasp">
    <object>box</object>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.3 0.62 0.28</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="carry" type="transport">
    <movement>constrained</movement>
    <fixed_axes>x y</fixed_axes>
    <path>
      <position>0.08 0.55 0.25</position>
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
    <failure/>
  </transition>
  <transition origin="put_down" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="let_go" destination="success_end">
    <success/>
  </transition>
  <transition origin="let_go" destination="fail_end">
    <timeout duration="20"/>
  </transition>
</statemachine>
