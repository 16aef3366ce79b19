<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign default" tests="56" failures="0" errors="0" skipped="0" time="57.208">
  <testsuite name="default: imc-i on identified" tests="56" failures="0" errors="0" skipped="0" time="57.208">
    <testcase name="run 0: delay_s=0.03 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.955">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.795 s</system-out>
    </testcase>
    <testcase name="run 1: delay_s=0.05 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.005">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.810 s</system-out>
    </testcase>
    <testcase name="run 2: delay_s=0.07 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.437">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.825 s</system-out>
    </testcase>
    <testcase name="run 3: delay_s=0.09 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.154">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.840 s</system-out>
    </testcase>
    <testcase name="run 4: delay_s=0.11 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.611">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.860 s</system-out>
    </testcase>
    <testcase name="run 5: delay_s=0.13 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.787">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.875 s</system-out>
    </testcase>
    <testcase name="run 6: delay_s=0.15 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.162">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.895 s</system-out>
    </testcase>
    <testcase name="run 7: delay_s=0.03 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.120">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: delay_s=0.05 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.114">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: delay_s=0.07 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.002">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: delay_s=0.09 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.046">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: delay_s=0.11 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.067">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: delay_s=0.13 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.015">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: delay_s=0.15 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.032">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: delay_s=0.03 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.018">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: delay_s=0.05 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.989">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: delay_s=0.07 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.029">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: delay_s=0.09 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.479">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: delay_s=0.11 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.984">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: delay_s=0.13 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.343">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: delay_s=0.15 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.230">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: delay_s=0.03 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.808">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: delay_s=0.05 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.842">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: delay_s=0.07 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.882">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: delay_s=0.09 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.242">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: delay_s=0.11 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="1.001">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: delay_s=0.13 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.863">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: delay_s=0.15 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.885">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: delay_s=0.03 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.687">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: delay_s=0.05 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.695">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: delay_s=0.07 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.700">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: delay_s=0.09 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.699">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: delay_s=0.11 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.666">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: delay_s=0.13 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.692">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: delay_s=0.15 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.718">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: delay_s=0.03 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.730">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: delay_s=0.05 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.762">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: delay_s=0.07 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.726">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: delay_s=0.09 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.742">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: delay_s=0.11 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.750">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: delay_s=0.13 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.751">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: delay_s=0.15 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.745">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: delay_s=0.03 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.844">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: delay_s=0.05 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.882">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: delay_s=0.07 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.863">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 45: delay_s=0.09 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.173">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 46: delay_s=0.11 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.449">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 47: delay_s=0.13 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.493">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 48: delay_s=0.15 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="1.440">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 49: delay_s=0.03 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.167">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 50: delay_s=0.05 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.188">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 51: delay_s=0.07 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.170">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 52: delay_s=0.09 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.007">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 53: delay_s=0.11 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.970">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 54: delay_s=0.13 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.216">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 55: delay_s=0.15 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="1.181">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
