//! Raw FFI to JSBSim (skeleton; see the jsbsim-sys issue).
