"""stp.experiments"""
