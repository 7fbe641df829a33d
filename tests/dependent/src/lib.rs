//! Nothing here: the tests in `tests/` are the point (quadsim used from another crate).
