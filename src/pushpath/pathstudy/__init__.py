"""Does the push path matter in physics? (issue 21): the studies that check the physics first."""
