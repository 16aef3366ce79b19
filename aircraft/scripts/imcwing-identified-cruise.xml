<?xml version="1.0"?>
<!-- Stock-JSBSim check of the identified flying wing: 60 s hands-off at the Newton
     trim of imcpitch trim (speed 18, plant identified), results/aircraft-envelope.csv.
     Run from the repository root:
       JSBSim with options root=. and script=aircraft/scripts/imcwing-identified-cruise.xml
     (each option written with two leading dashes) -->
<runscript name="imcwing-identified-cruise">
  <use aircraft="imcwing-identified" initialize="reset00"/>
  <run start="0.0" end="60.0" dt="0.001">
    <property value="0.18349272326450738">fcs/throttle-cmd-norm[0]</property>
    <property value="0.18349272326450738">fcs/throttle-cmd-norm[1]</property>
    <property value="-0.0026506587022804345">fcs/pitch-trim-cmd-norm</property>
    <event name="trim state">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0.18349272326450738"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0.18349272326450738"/>
      <set name="fcs/pitch-trim-cmd-norm" value="-0.0026506587022804345"/>
    </event>
    <event name="report" persistent="true">
      <condition>simulation/sim-time-sec ge 59.999</condition>
      <notify>
        <property>velocities/vt-fps</property>
        <property>position/h-sl-ft</property>
        <property>attitude/theta-deg</property>
        <property>aero/alpha-deg</property>
        <property>attitude/phi-deg</property>
      </notify>
    </event>
  </run>
</runscript>
