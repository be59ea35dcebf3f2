# tests for generator
