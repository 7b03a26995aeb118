//! siloscope-ui
