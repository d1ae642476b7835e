"""Does the push path matter in physics? (issue 21)"""
