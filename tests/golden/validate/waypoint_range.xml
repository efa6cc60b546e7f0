<statemachine>
  <state name="a" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0 0 0</position>
      <position>0 0 99</position>
    </path>
  </state>
  <state name="b" type="success"/>
  <transition origin="a" destination="b"><success/></transition>
</statemachine>
