<!-- Two strategies, branching on `failure`: a blind grasp over an empty spot of the table (it
     closes on nothing), then the described approach to the box, grasp and lift. The goal: the
     blind grasp leaves by `failure` to the second strategy, not by its grasp_lost exit (which
     holds in a grasp's state only once the grasp has ended), and the box is lifted at least
     10 cm, standing. -->
<statemachine name="failure_branch" initial="blind_over">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="box">
      <shape>box</shape>
      <size>0.05 0.05 0.08</size>
      <mass>0.1</mass>
      <position>0.2 0.6 0.04</position>
      <approach>0 0 -1</approach>
    </object>
  </environment>
  <state name="blind_over" type="move">
    <movement>free</movement>
    <hand_shape>parallel_preshape</hand_shape>
    <path>
      <position>0.05 0.55 0.05</position>
    </path>
  </state>
  <state name="blind_grasp" type="grasp">
    <object>box</object>
  </state>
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
      <position>0.2 0.6 0.22</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>
  <transition origin="blind_over" destination="blind_grasp">
    <success/>
  </transition>
  <transition origin="blind_over" destination="fail_end">
    <timeout duration="20"/>
  </transition>
  <transition origin="blind_grasp" destination="lift">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="blind_grasp" destination="approach">
    <failure/>
  </transition>
  <transition origin="blind_grasp" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="blind_grasp" destination="fail_end">
    <timeout duration="20"/>
  </transition>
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
