% differential test: lists nth

%? nth0(1, [a,b,c], E)
%? nth1(1, [a,b,c], E)
%? nth0(I, [a,b,c], E)
%? nth1(I, [a,b,a], a)
%? nth0(5, [a], E)
%? nth0(-1, [a], E)
