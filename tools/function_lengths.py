#!/usr/bin/env python3
# Lists functions longer than N lines (default 80) under a source tree: python3 tools/function_lengths.py src [N].
# A brace-matching scan of C++ text (comments, strings and preprocessor lines blanked), not a parser.
import re, sys, os
def strip(src):
    out=[];i=0;n=len(src)
    while i<n:
        c=src[i]
        if src.startswith('//',i):
            j=src.find('\n',i); j=n if j<0 else j; out.append(' '*(j-i)); i=j
        elif src.startswith('/*',i):
            j=src.find('*/',i+2); j=n if j<0 else j+2
            out.append(re.sub(r'[^\n]',' ',src[i:j])); i=j
        elif src.startswith('R"',i):
            m=re.match(r'R"([^(]*)\(',src[i:]); d=m.group(1); j=src.find(')'+d+'"',i)+len(d)+2
            out.append(re.sub(r'[^\n]',' ',src[i:j])); i=j
        elif c in '"\'':
            if c=="'" and i>0 and src[i-1].isalnum(): out.append(c); i+=1; continue  # digit separator
            j=i+1
            while j<n and src[j]!=c:
                j+= 2 if src[j]=='\\' else 1
            out.append(c+' '*(j-i-1)+c); i=j+1
        else: out.append(c); i+=1
    return ''.join(out)
def scan(path):
    raw=open(path,encoding='utf-8',errors='replace').read()
    raw=re.sub(r'(?m)^[ \t]*#.*(?:\\\n.*)*$',lambda m: re.sub(r'[^\n]',' ',m.group(0)),raw)
    s=strip(raw)
    res=[]; stack=[]; last=0
    for i,c in enumerate(s):
        if c=='{':
            head=s[last:i]; kind='other'
            infunc=any(k=='func' for k,_,_ in stack)
            h=' '.join(head.split())
            if not infunc:
                if re.match(r'^(namespace|extern)\b',h) or re.match(r'^namespace',h): kind='ns'
                elif re.search(r'\b(class|struct|union|enum)\b[^()]*$',h): kind='class'
                elif '(' in h and not re.search(r'=\s*$',h): kind='func'
            stack.append((kind,i,h)); last=i+1
        elif c=='}':
            if stack:
                kind,st,h=stack.pop()
                if kind=='func' and not any(k=='func' for k,_,_ in stack):
                    l0=s.count('\n',0,st)+1; l1=s.count('\n',0,i)+1
                    hh=re.sub(r'^template\s*<[^>]*>\s*','',h); m=re.search(r'([~\w:]+(?:operator\W+)?)\s*\(',hh)
                    name=m.group(1) if m else h[-60:]
                    res.append((l1-l0+1,l0,name))
            last=i+1
        elif c==';':
            last=i+1
    return res
lim=int(sys.argv[2]) if len(sys.argv)>2 else 80
for root,_,fs in os.walk(sys.argv[1]):
    for f in sorted(fs):
        if f.endswith(('.cpp','.hpp','.h','.cc')):
            p=os.path.join(root,f)
            for L,l0,name in scan(p):
                if L>lim: print(f"{p}:{l0}:{name}:{L}")
