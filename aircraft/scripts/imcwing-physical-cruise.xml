<?xml version="1.0"?>
<!-- Stock-JSBSim check of the physical flying wing: 60 s hands-off at the Newton
     trim of imcpitch trim (speed 18, plant physical), results/aircraft-envelope.csv.
     Run from the repository root:
       JSBSim with options root=. and script=aircraft/scripts/imcwing-physical-cruise.xml
     (each option written with two leading dashes) -->
<runscript name="imcwing-physical-cruise">
  <use aircraft="imcwing-physical" initialize="reset00"/>
  <run start="0.0" end="60.0" dt="0.001">
    <property value="0.18304875882587773">fcs/throttle-cmd-norm[0]</property>
    <property value="0.18304875882587773">fcs/throttle-cmd-norm[1]</property>
    <property value="-0.002648807397602638">fcs/pitch-trim-cmd-norm</property>
    <event name="trim state">
      <condition>simulation/sim-time-sec ge 0.0</condition>
      <set name="fcs/throttle-cmd-norm[0]" value="0.18304875882587773"/>
      <set name="fcs/throttle-cmd-norm[1]" value="0.18304875882587773"/>
      <set name="fcs/pitch-trim-cmd-norm" value="-0.002648807397602638"/>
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
