"""Setup: a Scene into numpy particle arrays (fluid lattice, walls, dummies, paddle, beach, bodies)."""
