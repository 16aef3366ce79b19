<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign default" tests="56" failures="0" errors="0" skipped="0" time="18.093">
  <testsuite name="default: imc-i on identified" tests="56" failures="0" errors="0" skipped="0" time="18.093">
    <testcase name="run 0: delay_s=0.03 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.343">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.795 s</system-out>
    </testcase>
    <testcase name="run 1: delay_s=0.05 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.344">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.810 s</system-out>
    </testcase>
    <testcase name="run 2: delay_s=0.07 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.349">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.825 s</system-out>
    </testcase>
    <testcase name="run 3: delay_s=0.09 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.349">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.840 s</system-out>
    </testcase>
    <testcase name="run 4: delay_s=0.11 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.356">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.860 s</system-out>
    </testcase>
    <testcase name="run 5: delay_s=0.13 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.359">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.875 s</system-out>
    </testcase>
    <testcase name="run 6: delay_s=0.15 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.408">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.895 s</system-out>
    </testcase>
    <testcase name="run 7: delay_s=0.03 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.339">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: delay_s=0.05 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.341">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: delay_s=0.07 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.346">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: delay_s=0.09 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.346">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: delay_s=0.11 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.349">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: delay_s=0.13 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.361">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: delay_s=0.15 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.406">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: delay_s=0.03 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.348">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: delay_s=0.05 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.330">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: delay_s=0.07 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.345">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: delay_s=0.09 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.337">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: delay_s=0.11 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.336">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: delay_s=0.13 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.428">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: delay_s=0.15 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.320">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: delay_s=0.03 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.277">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: delay_s=0.05 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.416">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: delay_s=0.07 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.284">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: delay_s=0.09 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.282">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: delay_s=0.11 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.283">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: delay_s=0.13 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.349">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: delay_s=0.15 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.369">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: delay_s=0.03 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.317">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: delay_s=0.05 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.350">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: delay_s=0.07 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.320">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: delay_s=0.09 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.238">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: delay_s=0.11 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.235">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: delay_s=0.13 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.252">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: delay_s=0.15 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.239">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: delay_s=0.03 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.277">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: delay_s=0.05 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.276">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: delay_s=0.07 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.319">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: delay_s=0.09 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.274">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: delay_s=0.11 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.274">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: delay_s=0.13 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.283">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: delay_s=0.15 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.270">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: delay_s=0.03 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.302">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: delay_s=0.05 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.313">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: delay_s=0.07 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.406">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 45: delay_s=0.09 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.429">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 46: delay_s=0.11 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.400">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 47: delay_s=0.13 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.294">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 48: delay_s=0.15 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.302">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 49: delay_s=0.03 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.313">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 50: delay_s=0.05 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.325">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 51: delay_s=0.07 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.324">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 52: delay_s=0.09 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.325">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 53: delay_s=0.11 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.251">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 54: delay_s=0.13 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.235">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 55: delay_s=0.15 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.249">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
