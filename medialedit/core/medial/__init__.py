"""medial"""
