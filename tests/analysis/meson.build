# tests for analysis
