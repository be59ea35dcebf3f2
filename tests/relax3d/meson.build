# tests for relax3d
