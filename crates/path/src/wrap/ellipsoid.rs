//! WrapEllipsoid (being written).
