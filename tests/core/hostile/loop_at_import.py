# exercise: tiny
while True:
    pass
