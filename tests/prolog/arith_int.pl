% differential test: arith int

%? X is 7 // 2, Y is -7 // 2, Z is 7 mod -2, W is -7 rem 2
%? X is 2 ** 10, Y is 2 ^ 62 - 2 ^ 61
%? X is max(3, 7), Y is min(2, 2.0), Z is abs(-5), S is sign(-3)
%? X is 17 >> 2, Y is 1 << 10, Z is 5 /\ 3, W is 5 \/ 3, V is 5 xor 3, U is \ 5
%? X is 7 / 2, Y is 8 / 2, Z is -8 / 3
%? X is gcd(12, 18), Y is msb(1000)
%? X is truncate(3.7), Y is round(2.5), Z is ceiling(2.1), W is floor(-2.1), V is integer(-2.5)
%? X is 10 div 3, Y is -10 div 3
%? X is cot(1)
%? X is 1 + a
%? X is Y + 1
%? X is 1 / 0
%? X is 2 ** -1
%? X is 2 ^ -1
%? X is 5 mod 0
