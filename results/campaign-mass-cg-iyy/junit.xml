<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign mass-cg-iyy" tests="45" failures="0" errors="0" skipped="0" time="78.714">
  <testsuite name="mass-cg-iyy: imc-i on identified" tests="45" failures="0" errors="0" skipped="0" time="78.714">
    <testcase name="run 0: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.342">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 1: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.708">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 2: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.695">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 3: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.766">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 4: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.400">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 5: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.774">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 6: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.893">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 7: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.659">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.606">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.360">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.869">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.754">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.509">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.464">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.281">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.485">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.510">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.715">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.307">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.297">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.582">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.851">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.986">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.445">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.811">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.086">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.963">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.852">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.359">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.381">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="3.279">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.853">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.036">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.578">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.298">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.404">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.953">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.733">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.528">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.322">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.627">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.712">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.908">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.473">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.302">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
