//! Modules and configurations of modik (being written).
