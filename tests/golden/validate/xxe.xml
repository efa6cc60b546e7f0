<?xml version="1.0"?>
<!DOCTYPE statemachine [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<statemachine>
  <state name="a" type="move"><movement>&secret;</movement></state>
</statemachine>
