//! Integration tests of tripod-study.
