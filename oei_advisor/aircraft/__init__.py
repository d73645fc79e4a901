"""aircraft"""
