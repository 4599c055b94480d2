"""Real-browser tests of the workbench (marker ``browser``)."""
