% differential test: printing

%? X = 'hello world'
%? X = [a|b]
%? X = 'A'
%? X = "it's"
%? X = 'it''s'
%? X = (a :- b, c ; d -> e)
%? X = - 1
%? X = -(1)
%? X = -(-(1))
%? X = 1 - -1
%? X = -(a)
%? X = (\+ a)
%? X = (a, b)
%? X = f((a, b))
%? X = {a, b}
%? X = 'x'(y)
%? X = f(';', '|', [])
%? X = (2 ^ 3) ^ 4
%? X = 1 - (2 - 3)
%? X = (1 - 2) - 3
%? X = - (1 + 2)
%? X = f(a = b)
%? X = (a :- b)
%? X = 'hello'('World')
%? X = [1.0, -2.5, 1.0e20, 1.0e-20]
%? X = ""
%? X = ''
%? X = 'a\nb'
%? X = f(A, B, A)
%? X = (a, b, c)
%? X = (- - a)
%? X = [a, 'B', "c", 1.5]
