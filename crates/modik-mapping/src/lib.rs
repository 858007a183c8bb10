//! modik-mapping (being written).
