//! Unit tests of the upgrade steps on tiny inline documents.
