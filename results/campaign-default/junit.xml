<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign default" tests="56" failures="0" errors="0" skipped="0" time="73.590">
  <testsuite name="default: imc-i on identified" tests="56" failures="0" errors="0" skipped="0" time="73.590">
    <testcase name="run 0: delay_s=0.03 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.610">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.795 s</system-out>
    </testcase>
    <testcase name="run 1: delay_s=0.05 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.370">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.810 s</system-out>
    </testcase>
    <testcase name="run 2: delay_s=0.07 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.380">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.825 s</system-out>
    </testcase>
    <testcase name="run 3: delay_s=0.09 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.317">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.840 s</system-out>
    </testcase>
    <testcase name="run 4: delay_s=0.11 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.453">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.860 s</system-out>
    </testcase>
    <testcase name="run 5: delay_s=0.13 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.578">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.875 s</system-out>
    </testcase>
    <testcase name="run 6: delay_s=0.15 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.896">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.895 s</system-out>
    </testcase>
    <testcase name="run 7: delay_s=0.03 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.282">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: delay_s=0.05 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.609">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: delay_s=0.07 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.360">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: delay_s=0.09 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.310">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: delay_s=0.11 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.337">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: delay_s=0.13 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.463">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: delay_s=0.15 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.320">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: delay_s=0.03 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.278">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: delay_s=0.05 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.365">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: delay_s=0.07 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.500">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: delay_s=0.09 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.394">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: delay_s=0.11 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.382">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: delay_s=0.13 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.545">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: delay_s=0.15 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.362">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: delay_s=0.03 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.243">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: delay_s=0.05 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.364">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: delay_s=0.07 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.189">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: delay_s=0.09 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.538">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: delay_s=0.11 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.804">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: delay_s=0.13 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.417">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: delay_s=0.15 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.274">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: delay_s=0.03 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.124">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: delay_s=0.05 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.098">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: delay_s=0.07 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.104">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: delay_s=0.09 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.093">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: delay_s=0.11 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.122">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: delay_s=0.13 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.092">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: delay_s=0.15 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="1.115">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: delay_s=0.03 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.131">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: delay_s=0.05 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.142">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: delay_s=0.07 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.116">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: delay_s=0.09 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.143">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: delay_s=0.11 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.141">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: delay_s=0.13 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.217">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: delay_s=0.15 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="1.115">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: delay_s=0.03 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.213">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: delay_s=0.05 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.202">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: delay_s=0.07 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.338">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 45: delay_s=0.09 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.684">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 46: delay_s=0.11 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.260">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 47: delay_s=0.13 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.393">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 48: delay_s=0.15 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.265">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 49: delay_s=0.03 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.078">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 50: delay_s=0.05 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.093">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 51: delay_s=0.07 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.085">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 52: delay_s=0.09 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.166">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 53: delay_s=0.11 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.128">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 54: delay_s=0.13 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.375">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 55: delay_s=0.15 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.617">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
