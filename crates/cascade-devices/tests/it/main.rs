//! The integration tests of `cascade-devices`, one binary.

mod actuator;
mod sensor;
