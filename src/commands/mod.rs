//! One file per subcommand.

pub mod check;
pub mod compile;
pub mod explain;
pub mod model;
