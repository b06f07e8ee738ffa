//! Simulation of the leg under control (issue "leg-sim"): so far only the dependency on
//! `leg-dynamics`; the integrators, the paper's study and the CLI are still to come.
