<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign default" tests="56" failures="0" errors="0" skipped="0" time="43.863">
  <testsuite name="default: imc-i on identified" tests="56" failures="0" errors="0" skipped="0" time="43.863">
    <testcase name="run 0: delay_s=0.03 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.876">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.795 s</system-out>
    </testcase>
    <testcase name="run 1: delay_s=0.05 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.923">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.810 s</system-out>
    </testcase>
    <testcase name="run 2: delay_s=0.07 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.099">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.825 s</system-out>
    </testcase>
    <testcase name="run 3: delay_s=0.09 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.983">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.840 s</system-out>
    </testcase>
    <testcase name="run 4: delay_s=0.11 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.895">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.860 s</system-out>
    </testcase>
    <testcase name="run 5: delay_s=0.13 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.909">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.875 s</system-out>
    </testcase>
    <testcase name="run 6: delay_s=0.15 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.008">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.895 s</system-out>
    </testcase>
    <testcase name="run 7: delay_s=0.03 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.875">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: delay_s=0.05 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.879">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: delay_s=0.07 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.863">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: delay_s=0.09 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.893">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: delay_s=0.11 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.893">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: delay_s=0.13 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.871">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: delay_s=0.15 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.873">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: delay_s=0.03 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.871">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: delay_s=0.05 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.888">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: delay_s=0.07 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="1.012">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: delay_s=0.09 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.941">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: delay_s=0.11 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.953">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: delay_s=0.13 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.908">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: delay_s=0.15 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.902">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: delay_s=0.03 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.776">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: delay_s=0.05 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.753">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: delay_s=0.07 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.750">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: delay_s=0.09 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.768">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: delay_s=0.11 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.776">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: delay_s=0.13 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.768">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: delay_s=0.15 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.787">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: delay_s=0.03 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.626">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: delay_s=0.05 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.641">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: delay_s=0.07 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.635">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: delay_s=0.09 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.639">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: delay_s=0.11 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.643">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: delay_s=0.13 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.620">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: delay_s=0.15 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.639">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: delay_s=0.03 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.635">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: delay_s=0.05 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.637">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: delay_s=0.07 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.632">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: delay_s=0.09 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.641">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: delay_s=0.11 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.669">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: delay_s=0.13 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.652">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: delay_s=0.15 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.639">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: delay_s=0.03 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.722">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: delay_s=0.05 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.756">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: delay_s=0.07 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.747">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 45: delay_s=0.09 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.769">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 46: delay_s=0.11 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.760">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 47: delay_s=0.13 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.773">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 48: delay_s=0.15 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.771">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 49: delay_s=0.03 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.626">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 50: delay_s=0.05 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.753">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 51: delay_s=0.07 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.664">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 52: delay_s=0.09 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.687">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 53: delay_s=0.11 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.679">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 54: delay_s=0.13 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.669">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 55: delay_s=0.15 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.844">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
