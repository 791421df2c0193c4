"""stp.lang"""
