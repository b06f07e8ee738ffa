//! Python bindings of quadleg (issue "pyquadleg"): so far only the dependency on
//! `leg-dynamics`; the PyO3 module is still to come.
