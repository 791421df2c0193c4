"""stp.sim"""
