% differential test: arith float

%? X is 1.0 + 2
%? X is 0.1 + 0.2
%? X is sqrt(2), Y is sqrt(16)
%? X is 10.0 ** 15, Y is 10.0 ** 14, Z is 1.0e-5, W is 0.0001
%? X is pi, Y is e
%? X is float(3), Y is float_integer_part(3.7), Z is float_fractional_part(-1.5)
%? X is 2.0 * 3, Y is 6.0 / 4
%? X is 1.0e300 * 1.0e10
%? X is sqrt(-1)
%? X is log(0)
%? X is 3.0, Y is -0.0, Z is 123456789.0 * 1000000
%? X is sin(0.0), Y is cos(0.0), Z is atan2(1.0, 1.0)
%? X is exp(1), Y is log(10), Z is log(8) / log(2)
%? X is 5 - 2.5, Y is -(3.0)
