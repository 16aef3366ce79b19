<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign mass-cg-iyy" tests="45" failures="0" errors="0" skipped="0" time="28.611">
  <testsuite name="mass-cg-iyy: imc-i on identified" tests="45" failures="0" errors="0" skipped="0" time="28.611">
    <testcase name="run 0: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.527">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 1: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.509">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 2: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.550">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 3: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.559">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 4: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.641">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 5: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.694">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 6: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.847">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 7: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.711">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.550">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.517">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.556">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.734">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.689">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.687">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.676">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.698">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.543">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.667">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.600">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.537">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.669">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.512">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.526">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.513">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.493">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.628">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.528">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.513">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.501">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.485">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.204">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.704">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.566">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.538">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.521">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.718">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.703">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.520">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.623">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.489">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.978">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.662">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.517">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.508">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="0.498">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
