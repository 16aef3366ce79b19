<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="imcpitch campaign default" tests="56" failures="0" errors="0" skipped="0" time="40.103">
  <testsuite name="default: imc-i on identified" tests="56" failures="0" errors="0" skipped="0" time="40.103">
    <testcase name="run 0: delay_s=0.03 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.918">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.795 s</system-out>
    </testcase>
    <testcase name="run 1: delay_s=0.05 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="0.989">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.810 s</system-out>
    </testcase>
    <testcase name="run 2: delay_s=0.07 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.063">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.825 s</system-out>
    </testcase>
    <testcase name="run 3: delay_s=0.09 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.063">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.840 s</system-out>
    </testcase>
    <testcase name="run 4: delay_s=0.11 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.116">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.860 s</system-out>
    </testcase>
    <testcase name="run 5: delay_s=0.13 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.112">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.875 s</system-out>
    </testcase>
    <testcase name="run 6: delay_s=0.15 speed_m_s=12" classname="imcpitch.default.imc-i.identified" time="1.010">
      <system-out>flight failed: airspeed 9.00 m/s below limit at t = 8.895 s</system-out>
    </testcase>
    <testcase name="run 7: delay_s=0.03 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.586">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 8: delay_s=0.05 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.577">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 9: delay_s=0.07 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.941">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 10: delay_s=0.09 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.833">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 11: delay_s=0.11 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.958">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 12: delay_s=0.13 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="0.822">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 13: delay_s=0.15 speed_m_s=13.86" classname="imcpitch.default.imc-i.identified" time="1.027">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 14: delay_s=0.03 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.645">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 15: delay_s=0.05 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.965">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 16: delay_s=0.07 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.972">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 17: delay_s=0.09 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.619">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 18: delay_s=0.11 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.635">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 19: delay_s=0.13 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.546">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 20: delay_s=0.15 speed_m_s=15.71" classname="imcpitch.default.imc-i.identified" time="0.547">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 21: delay_s=0.03 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.880">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 22: delay_s=0.05 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.866">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 23: delay_s=0.07 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.711">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 24: delay_s=0.09 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.487">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 25: delay_s=0.11 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.506">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 26: delay_s=0.13 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.519">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 27: delay_s=0.15 speed_m_s=17.57" classname="imcpitch.default.imc-i.identified" time="0.684">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 28: delay_s=0.03 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.458">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 29: delay_s=0.05 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.520">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 30: delay_s=0.07 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.514">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 31: delay_s=0.09 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.403">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 32: delay_s=0.11 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.400">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 33: delay_s=0.13 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.453">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 34: delay_s=0.15 speed_m_s=19.43" classname="imcpitch.default.imc-i.identified" time="0.672">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 35: delay_s=0.03 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.730">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 36: delay_s=0.05 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.742">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 37: delay_s=0.07 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.737">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 38: delay_s=0.09 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.756">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 39: delay_s=0.11 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.756">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 40: delay_s=0.13 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.770">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 41: delay_s=0.15 speed_m_s=21.29" classname="imcpitch.default.imc-i.identified" time="0.798">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 42: delay_s=0.03 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.469">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 43: delay_s=0.05 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.460">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 44: delay_s=0.07 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.466">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 45: delay_s=0.09 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.538">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 46: delay_s=0.11 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.558">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 47: delay_s=0.13 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.862">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 48: delay_s=0.15 speed_m_s=23.14" classname="imcpitch.default.imc-i.identified" time="0.894">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 49: delay_s=0.03 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.684">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 50: delay_s=0.05 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.709">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 51: delay_s=0.07 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.660">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 52: delay_s=0.09 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.649">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 53: delay_s=0.11 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.496">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 54: delay_s=0.13 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.623">
      <system-out>flight completed</system-out>
    </testcase>
    <testcase name="run 55: delay_s=0.15 speed_m_s=25" classname="imcpitch.default.imc-i.identified" time="0.729">
      <system-out>flight completed</system-out>
    </testcase>
  </testsuite>
</testsuites>
