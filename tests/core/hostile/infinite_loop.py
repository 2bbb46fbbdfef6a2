# exercise: tiny
def square(x):
    while True:
        pass


def norm(vector):
    while True:
        x = 1
