<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign mass-cg-iyy" tests="45" failures="0" errors="0" skipped="0" time="97.444">
  <testsuite name="mass-cg-iyy: imc-i on identified" tests="45" failures="0" errors="0" skipped="0" time="97.444">
    <testcase name="run 0: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.701">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 1: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.771">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 2: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.056">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 3: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.687">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 4: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.486">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 5: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.180">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 6: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.981">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 7: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.838">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.806">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.375">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.819">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.713">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.630">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.887">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=-10 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.350">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="4.220">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.120">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.295">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.810">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.695">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="3.563">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.668">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.346">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.445">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.446">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.905">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.728">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.809">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.390">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=0 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.708">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: cg_pct=-6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="3.297">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: cg_pct=-3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.977">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: cg_pct=0 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="3.589">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: cg_pct=3 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.899">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: cg_pct=6 delay_s=0.0632 iyy_pct=-20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.789">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: cg_pct=-6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.849">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: cg_pct=-3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.549">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: cg_pct=0 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.391">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: cg_pct=3 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.017">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: cg_pct=6 delay_s=0.0632 iyy_pct=0 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.790">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: cg_pct=-6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="4.047">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: cg_pct=-3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.389">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: cg_pct=0 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.344">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: cg_pct=3 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="2.413">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: cg_pct=6 delay_s=0.0632 iyy_pct=20 mass_pct=20 speed_m_s=18" classname="imcpitch.mass-cg-iyy.imc-i.identified" time="1.675">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
